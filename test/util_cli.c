/* hillwalk — test helpers: the CLI, temporary folders, files.  See test/util.h. */
#include "test/util.h"

#include "core/hw.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/wait.h>
#include <unistd.h>

const char *hwt_hillwalk(void)
{
    const char *b = getenv("HILLWALK");
    return b && *b ? b : "build/hillwalk";
}

int hwt_run(const char *args, char *out, size_t n)
{
    const char *bin = hwt_hillwalk();
    size_t len = strlen(bin) + strlen(args) + 16;
    char *cmd = malloc(len);
    if (!cmd)
        return -1;
    snprintf(cmd, len, "%s %s 2>&1", bin, args);
    FILE *p = popen(cmd, "r");
    free(cmd);
    if (!p)
        return -1;
    size_t got = 0;
    char sink[4096];
    for (;;) {
        size_t room = n > got + 1 ? n - 1 - got : 0;
        size_t r = room ? fread(out + got, 1, room, p) : fread(sink, 1, sizeof sink, p);
        if (r == 0)
            break;
        if (room)
            got += r;
    }
    if (n)
        out[got] = '\0';
    int st = pclose(p);
    return st != -1 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int hwt_mkdtemp(char *dir, size_t n, const char *tag)
{
    int w = snprintf(dir, n, "/tmp/hw_%s_XXXXXX", tag);
    if (w < 0 || (size_t)w >= n)
        return -1;
    return mkdtemp(dir) ? 0 : -1;
}

int hwt_rmtree(const char *dir)
{
    return hw_remove_tree(dir);
}

char *hwt_read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 1 << 16, got = 0;
    char *buf = malloc(cap);
    while (buf) {
        got += fread(buf + got, 1, cap - 1 - got, f);
        if (got < cap - 1)
            break;
        char *nb = realloc(buf, 2 * cap);
        if (!nb) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = nb;
        cap *= 2;
    }
    int bad = ferror(f);
    fclose(f);
    if (!buf || bad) {
        free(buf);
        return NULL;
    }
    buf[got] = '\0';
    if (len)
        *len = got;
    return buf;
}

int hwt_write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    int bad = fputs(text, f) < 0;
    bad |= fclose(f) != 0;
    return bad ? -1 : 0;
}

int hwt_count_in_file(const char *path, const char *needle, int *lines)
{
    size_t len;
    char *buf = hwt_read_file(path, &len);
    if (!buf)
        return -1;
    int hits = 0, nl = 0;
    for (size_t i = 0; i < len; i++)
        nl += buf[i] == '\n';
    if (*needle)
        for (const char *p = buf; (p = strstr(p, needle)); p++)
            hits++;
    free(buf);
    if (lines)
        *lines = nl;
    return hits;
}

int hwt_spawn_logged(const char *log, const char *const *args)
{
    pid_t pid = fork();
    if (pid != 0)
        return (int)pid;
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
        _exit(127);
    dup2(fd, 1);
    dup2(fd, 2);
    const char *argv[40];
    int k = 0;
    argv[k++] = hwt_hillwalk();
    for (int i = 0; args[i] && k < 39; i++)
        argv[k++] = args[i];
    argv[k] = NULL;
    execv(argv[0], (char *const *)argv);
    _exit(127);
}

int hwt_checkpoint_generation(const char *path)
{
    char *s = hwt_read_file(path, NULL);
    if (s == NULL)
        return -1;
    const char *g = strstr(s, "\ngeneration ");
    int gen = g ? atoi(g + 12) : -1;
    free(s);
    return gen;
}

int hwt_kill_after_checkpoint(const char *const *args, const char *dir, int min_gen, int nap_ms,
                              int max_naps)
{
    pid_t pid = (pid_t)hwt_spawn_logged("/dev/null", args);
    if (pid < 0)
        return -1;
    char path[1024];
    snprintf(path, sizeof path, "%s/checkpoint.txt", dir);
    struct timespec nap = {nap_ms / 1000, (long)(nap_ms % 1000) * 1000000L};
    int gen = -1, ws = 0;
    for (int k = 0; k < max_naps && gen < min_gen; k++) {
        if (waitpid(pid, &ws, WNOHANG) == pid)
            return -1; /* it ended before it could be killed */
        nanosleep(&nap, NULL);
        gen = hwt_checkpoint_generation(path);
    }
    int sent = kill(pid, SIGKILL);
    if (waitpid(pid, &ws, 0) != pid || sent != 0 || gen < min_gen)
        return -1;
    if (!WIFSIGNALED(ws) || WTERMSIG(ws) != SIGKILL)
        return -1;
    return hwt_checkpoint_generation(path);
}
