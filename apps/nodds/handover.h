/* hillwalk CLI — the hand-over from build/hillwalk to hillwalk-dds beside it (apps/main.c).
 *
 * build/hillwalk is linked without dds/ and (when the C library's archives are there) statically,
 * without the dynamic loader; hillwalk-dds is the same program linked dynamically with dds/.  The
 * command lines that need what only the dynamic one can do (DDS; the clamped fit's NLopt, which
 * study/clamped_fit.c loads with dlopen) run there, in this process (execv: same process id, same
 * standard streams, its exit status). */
#ifndef HW_APPS_NODDS_HANDOVER_H
#define HW_APPS_NODDS_HANDOVER_H

/* Replace this process by hillwalk-dds of this executable's folder with arguments argv (argv[0]
 * the program name, argv[1] the command); `what` (the command or option) needs `lib` there, for
 * the message.  Returns (status 1, after a message on stderr) only when it cannot. */
int hw_handover(const char *what, const char *lib, char **argv);

#endif
