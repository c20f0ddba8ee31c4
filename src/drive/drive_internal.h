/* Private helpers shared by the files of src/drive (not installed). */
#ifndef LIFTVIB_DRIVE_INTERNAL_H
#define LIFTVIB_DRIVE_INTERNAL_H

/* M_PI is not in strict C11 / POSIX; spell pi out once. */
#define DRIVE_PI 3.14159265358979323846

#endif
