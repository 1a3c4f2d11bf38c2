// main.cpp - pronk_sim entry: parse flags, open the host, run, print the summary line.
#include <csignal>
#include <cstdio>
#include <cstring>
#include "host.h"

static void on_signal(int) { host::g_stop = 1; }

int main(int argc, char **argv) {
    host::Options opt;
    std::string err;
    int p = host::parse_options(argc, argv, opt, err);
    if (p == 1) return 0;
    if (p < 0) {
        std::fprintf(stderr, "pronk_sim: %s\n", err.c_str());
        return 2;
    }
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;  // no SA_RESTART: select / nanosleep return EINTR
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    host::Host h(opt);
    if (!h.open(err)) {
        std::fprintf(stderr, "pronk_sim: %s\n", err.c_str());
        return 1;
    }
    return h.run();
}
