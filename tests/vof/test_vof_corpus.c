/* test_vof_corpus.c — replays tests/corpus/vof through the fuzz entry point
 * and checks each file's status and message against MANIFEST (lines
 * "FILE<TAB>STATUS<TAB>TEXT IN THE MESSAGE"; STATUS is ok or a dr_status
 * name). argv[1] = the corpus directory. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "vof_fuzz_input.h"

int main(int argc, char **argv)
{
    if (argc < 2) {
        printf("usage: test_vof_corpus CORPUS_DIR\n");
        return EXIT_FAILURE;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/MANIFEST", argv[1]);
    FILE *m = fopen(path, "r");
    if (!th_check(m != NULL, "cannot open %s", path))
        return th_finish("vof_corpus");
    char line[2048];
    int entries = 0;
    while (fgets(line, sizeof line, m)) {
        line[strcspn(line, "\n")] = '\0';
        if (!line[0] || line[0] == '#')
            continue;
        char *name = strtok(line, "\t"), *status = strtok(NULL, "\t"), *text = strtok(NULL, "\t");
        if (!th_check(name && status, "bad MANIFEST line"))
            continue;
        snprintf(path, sizeof path, "%s/%s", argv[1], name);
        FILE *f = fopen(path, "rb");
        if (!th_check(f != NULL, "cannot open %s", path))
            continue;
        fseek(f, 0, SEEK_END);
        long size = ftell(f);
        fseek(f, 0, SEEK_SET);
        unsigned char *buf = malloc((size_t)size + 1);
        size_t got = fread(buf, 1, (size_t)size, f);
        fclose(f);
        dr_error err;
        dr_error_clear(&err);
        dr_status s = vof_fuzz_run(buf, got, &err);
        const char *want = strcmp(status, "ok") == 0 ? dr_status_name(DR_OK) : status;
        th_check(strcmp(dr_status_name(s), want) == 0, "%s: status \"%s\", want \"%s\" (%s)", name,
                 dr_status_name(s), want, err.message);
        if (text)
            th_check(strstr(err.message, text) != NULL, "%s: message \"%s\" lacks \"%s\"", name,
                     err.message, text);
        printf("%-32s %-14s %s\n", name, dr_status_name(s), s ? err.message : "");
        free(buf);
        entries++;
    }
    fclose(m);
    th_check(entries >= 20, "%d corpus entries, want the whole corpus", entries);
    return th_finish("vof_corpus");
}
