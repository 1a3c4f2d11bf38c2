// options.cpp - flag parsing for pronk_sim ("--flag value" or "--flag=value").
#include "options.h"
#include "faults.h"
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace host {

// "--mass-scale" for field mass_scale.
static std::string perturb_flag(int i) {
    std::string f = std::string("--") + pks_perturb_name(i);
    for (char &ch : f)
        if (ch == '_') ch = '-';
    return f;
}

// Index of the perturbation field of flag a, -1 if none.
static int perturb_index(const std::string &a) {
    for (int i = 0; i < pks_perturb_count(); ++i)
        if (a == perturb_flag(i)) return i;
    return -1;
}

void print_usage(const char *prog) {
    std::printf("usage: %s [flags]\n"
                "MuJoCo 2.2 emulation of the Go1 / Aliengo motors at 1 kHz over LCM (docs/protocol.md).\n"
                "  --robot go1|aliengo        robot model (default go1)\n"
                "  --model-dir DIR            folder with <robot>.xml (default sim_host/models)\n"
                "  --scene flat|start-platform|land-platform   (default flat)\n"
                "  --platform-h H             platform height [m] (start platform: robot starts on it)\n"
                "  --platform-x X, --platform-y Y, --platform-yaw YAW\n"
                "                             platform centre [m] and yaw [rad] (start or landing platform)\n"
                "  --platform-sx SX, --platform-sy SY   platform full size [m] (default 1.0 x 1.0)\n"
                "  --init-yaw YAW             initial heading [rad] (default 0)\n"
                "  --seed N                   sensor-noise seed (default 0)\n"
                "  --imu-noise S              gyro noise std [rad/s], accel std 10*S [m/s^2] (default 0)\n"
                "  --settle-ticks N           built-in stand PD ticks before tick 0 (default 500)\n"
                "  --mode lockstep|realtime   (default lockstep)\n"
                "  --duration SEC             sim seconds to run (default 10)\n"
                "  --log FILE                 LCM event log of everything published and received,\n"
                "                             timestamps = sim time (tick * 1000 us)\n"
                "  --log-exclude REGEX        received channels matching REGEX are not logged\n"
                "  --lcm-url URL              LCM provider (default: LCM's default / $LCM_DEFAULT_URL)\n"
                "  --timeout-ms MS            lockstep: re-send low_state after MS of silence (default 20)\n"
                "  --giveup-s S               lockstep: fail after S seconds without an answer (default 5)\n"
                "  --damping-ms MS            real time: damping after MS without a command (default 20)\n"
                "  --no-truth                 do not publish ground_truth\n"
                "  --fault-drop P             per tick, with probability P the low_state's first copy\n"
                "                             is lost (lockstep: the retransmit delivers it)\n"
                "  --fault-dup P              ... the low_state is sent twice\n"
                "  --fault-drop-cmd P         ... the first low_cmd answering the tick is lost\n"
                "  --fault-delay P            lockstep: ... the low_state is sent --fault-delay-ms late\n"
                "  --fault-delay-ms MS        (default 5).  Faults are decided from (--seed, tick): the\n"
                "                             same flags give the same faults; in lockstep the log and\n"
                "                             the trajectory do not change\n"
                "  --fault-stop-at-tick N     state-stream outage from tick N: real time: no low_state\n"
                "                             (not logged) for --fault-stop-ms ticks while the physics\n"
                "                             goes on; lockstep: the host pauses --fault-stop-ms of wall\n"
                "                             time before it sends low_state N (the sim cannot advance)\n"
                "  --fault-stop-after-liftoff D   ... from D ticks after lift-off (the first tick no\n"
                "                             foot carries %.0f N, after all four did)\n"
                "  --fault-stop-ms MS         outage length (real time: default 0 = to the end;\n"
                "                             lockstep: required, > 0)\n"
                "  --quiet                    no warnings, only the summary line\n"
                "  --help                     this text\n"
                "Exit status: 0 done, 1 setup error, 2 usage error, 3 lockstep gave up.\n",
                prog, kLiftoffFootN);
    std::printf("A robot that is not the model (the controller is not told; nominal = the model):\n");
    for (int i = 0; i < pks_perturb_count(); ++i) {
        double r[3];
        pks_perturb_range(i, r);
        std::printf("  %-26s %s [%s], nominal %g, range [%g, %g]\n", perturb_flag(i).c_str(),
                    pks_perturb_what(i), pks_perturb_unit(i), r[0], r[1], r[2]);
    }
}

static bool to_double(const char *s, double &v) {
    char *end = nullptr;
    errno = 0;
    v = std::strtod(s, &end);
    return errno == 0 && end != s && *end == '\0';
}

static bool to_long(const char *s, long long &v) {
    char *end = nullptr;
    errno = 0;
    v = std::strtoll(s, &end, 10);
    return errno == 0 && end != s && *end == '\0';
}

int parse_options(int argc, char **argv, Options &o, std::string &err) {
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i], val;
        bool has_val = false;
        size_t eq = a.find('=');
        if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
            val = a.substr(eq + 1);
            a = a.substr(0, eq);
            has_val = true;
        }
        auto need = [&](std::string &out) {
            if (has_val) {
                out = val;
                return true;
            }
            if (i + 1 >= argc) {
                err = "flag " + a + " needs a value";
                return false;
            }
            out = argv[++i];
            return true;
        };
        auto num = [&](double &out) {
            std::string s;
            if (!need(s)) return false;
            if (!to_double(s.c_str(), out)) {
                err = "flag " + a + ": not a number: '" + s + "'";
                return false;
            }
            return true;
        };
        auto integer = [&](long long &out, long long lo) {
            std::string s;
            if (!need(s)) return false;
            if (!to_long(s.c_str(), out) || out < lo) {
                err = "flag " + a + ": bad integer '" + s + "'";
                return false;
            }
            return true;
        };
        std::string s;
        long long n = 0;
        if (a == "--help" || a == "-h") {
            print_usage(argv[0]);
            return 1;
        } else if (a == "--robot") {
            if (!need(o.robot)) return -1;
        } else if (a == "--model-dir") {
            if (!need(o.model_dir)) return -1;
        } else if (a == "--scene") {
            if (!need(s)) return -1;
            if (s == "flat") o.scene = PKS_SCENE_FLAT;
            else if (s == "start-platform") o.scene = PKS_SCENE_START_PLATFORM;
            else if (s == "land-platform") o.scene = PKS_SCENE_LAND_PLATFORM;
            else {
                err = "unknown scene '" + s + "' (flat | start-platform | land-platform)";
                return -1;
            }
        } else if (a == "--platform-h") {
            if (!num(o.platform_h)) return -1;
        } else if (a == "--platform-x") {
            if (!num(o.platform_x)) return -1;
        } else if (a == "--platform-y") {
            if (!num(o.platform_y)) return -1;
        } else if (a == "--platform-yaw") {
            if (!num(o.platform_yaw)) return -1;
        } else if (a == "--platform-sx") {
            if (!num(o.platform_sx)) return -1;
        } else if (a == "--platform-sy") {
            if (!num(o.platform_sy)) return -1;
        } else if (a == "--init-yaw") {
            if (!num(o.init_yaw)) return -1;
        } else if (a == "--seed") {
            if (!integer(n, 0)) return -1;
            o.seed = (unsigned long long)n;
        } else if (a == "--imu-noise") {
            if (!num(o.imu_noise)) return -1;
        } else if (a == "--settle-ticks") {
            if (!integer(n, 0)) return -1;
            o.settle_ticks = (int)n;
        } else if (a == "--mode") {
            if (!need(s)) return -1;
            if (s == "lockstep") o.mode = Mode::Lockstep;
            else if (s == "realtime") o.mode = Mode::Realtime;
            else {
                err = "unknown mode '" + s + "' (lockstep | realtime)";
                return -1;
            }
        } else if (a == "--duration") {
            if (!num(o.duration)) return -1;
        } else if (a == "--log") {
            if (!need(o.log)) return -1;
        } else if (a == "--log-exclude") {
            if (!need(o.log_exclude)) return -1;
        } else if (a == "--lcm-url") {
            if (!need(o.lcm_url)) return -1;
        } else if (a == "--timeout-ms") {
            if (!integer(n, 1)) return -1;
            o.timeout_ms = (int)n;
        } else if (a == "--giveup-s") {
            if (!num(o.giveup_s)) return -1;
        } else if (a == "--damping-ms") {
            if (!integer(n, 1)) return -1;
            o.damping_ms = (int)n;
        } else if (a == "--fault-drop") {
            if (!num(o.fault_drop)) return -1;
        } else if (a == "--fault-dup") {
            if (!num(o.fault_dup)) return -1;
        } else if (a == "--fault-drop-cmd") {
            if (!num(o.fault_drop_cmd)) return -1;
        } else if (a == "--fault-delay") {
            if (!num(o.fault_delay)) return -1;
        } else if (a == "--fault-delay-ms") {
            if (!integer(n, 0)) return -1;
            o.fault_delay_ms = (int)n;
        } else if (a == "--fault-stop-at-tick") {
            if (!integer(o.fault_stop_at_tick, 0)) return -1;
        } else if (a == "--fault-stop-after-liftoff") {
            if (!integer(o.fault_stop_after_liftoff, 0)) return -1;
        } else if (a == "--fault-stop-ms") {
            if (!integer(n, 0)) return -1;
            o.fault_stop_ms = (int)n;
        } else if (perturb_index(a) >= 0) {
            if (!num(*pks_perturb_field(&o.perturb, perturb_index(a)))) return -1;
        } else if (a == "--no-truth") {
            o.truth = false;
        } else if (a == "--quiet") {
            o.quiet = true;
        } else {
            err = "unknown flag '" + std::string(argv[i]) + "' (see --help)";
            return -1;
        }
    }
    if (o.duration <= 0) {
        err = "--duration must be > 0";
        return -1;
    }
    if (o.giveup_s <= 0) {
        err = "--giveup-s must be > 0";
        return -1;
    }
    if (o.imu_noise < 0) {
        err = "--imu-noise must be >= 0";
        return -1;
    }
    for (double p : {o.fault_drop, o.fault_dup, o.fault_drop_cmd, o.fault_delay})
        if (!(p >= 0.0 && p <= 1.0)) {
            err = "--fault-* probabilities must be in [0, 1]";
            return -1;
        }
    if (o.fault_stop_at_tick >= 0 && o.fault_stop_after_liftoff >= 0) {
        err = "--fault-stop-at-tick and --fault-stop-after-liftoff exclude each other";
        return -1;
    }
    if (o.mode == Mode::Lockstep && o.fault_stop_ms == 0 &&
        (o.fault_stop_at_tick >= 0 || o.fault_stop_after_liftoff >= 0)) {
        err = "lockstep: a state-stream outage is a host pause: --fault-stop-ms must be > 0";
        return -1;
    }
    char perr[256];
    if (pks_perturb_check(&o.perturb, perr, (int)sizeof perr) != 0) {
        err = std::string(perr) + " (--help lists the ranges)";
        return -1;
    }
    if (o.platform_h < 0) {
        err = "--platform-h must be >= 0";
        return -1;
    }
    if (o.platform_sx <= 0 || o.platform_sy <= 0) {
        err = "platform size must be > 0";
        return -1;
    }
    return 0;
}

}  // namespace host
