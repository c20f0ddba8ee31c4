/* One entry point per subcommand, each in cli/cmd_<name>.c. */
#ifndef LIFTVIB_COMMANDS_H
#define LIFTVIB_COMMANDS_H

int cmd_modes(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_check(int argc, char **argv);
int cmd_resonance(int argc, char **argv);
int cmd_report(int argc, char **argv);
int cmd_import(int argc, char **argv);
int cmd_filter(int argc, char **argv);
int cmd_psd(int argc, char **argv);
int cmd_spectrogram(int argc, char **argv);
int cmd_ride(int argc, char **argv);
int cmd_identify(int argc, char **argv);
int cmd_torque(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_study(int argc, char **argv);

#endif
