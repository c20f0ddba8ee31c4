/* libliftvib.so holds the whole static library (linked as a whole archive); a shared
 * library target needs at least one source of its own. */
typedef int lv_shared_translation_unit_is_not_empty;
