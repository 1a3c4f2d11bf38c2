// host.cpp - setup, LCM dispatch, publishing and the event log (shared by both modes).
#include "host.h"
#include <cstdio>
#include <cstring>
#include <ctime>
#include "pronk_channels.h"
#include "pronk_lcm.h"
#include "rx.h"

namespace host {

volatile int g_stop = 0;

Host::~Host() {
    if (log) lcm_eventlog_destroy(log);
    if (lcm) lcm_destroy(lcm);
    if (sim) pks_destroy(sim);
}

bool Host::open(std::string &err) {
    pks_config_t cfg;
    pks_config_default(&cfg);
    cfg.robot = opt.robot.c_str();
    cfg.model_dir = opt.model_dir.c_str();
    cfg.scene = opt.scene;
    cfg.platform_h = opt.platform_h;
    cfg.platform_xy[0] = opt.platform_x;
    cfg.platform_xy[1] = opt.platform_y;
    cfg.platform_yaw = opt.platform_yaw;
    cfg.platform_size[0] = opt.platform_sx;
    cfg.platform_size[1] = opt.platform_sy;
    cfg.init_yaw = opt.init_yaw;
    cfg.seed = opt.seed;
    cfg.imu_noise = opt.imu_noise;
    cfg.settle_ticks = opt.settle_ticks;
    cfg.perturb = opt.perturb;
    char e[1024] = "";
    sim = pks_create(&cfg, e, sizeof e);
    if (!sim) {
        err = std::string("sim core: ") + e;
        return false;
    }
    lcm = pronk_lcm_create(opt.lcm_url.empty() ? nullptr : opt.lcm_url.c_str());
    if (!lcm) {
        err = "lcm_create failed for '" + opt.lcm_url +
            "' (udpm needs a multicast route: ip route add 224.0.0.0/4 dev lo)";
        return false;
    }
    if (!opt.log_exclude.empty()) {
        try {
            log_exclude = std::regex(opt.log_exclude);
        } catch (const std::regex_error &) {
            err = "bad --log-exclude regex '" + opt.log_exclude + "'";
            return false;
        }
        log_filter = true;
    }
    if (!opt.log.empty()) {
        log = lcm_eventlog_create(opt.log.c_str(), "w");
        if (!log) {
            err = "cannot write log " + opt.log;
            return false;
        }
    }
    lcm_subscribe(lcm, ".*", &Host::on_message, this);
    return true;
}

void Host::log_event(const char *ch, const void *data, int len) {
    if (!log) return;
    lcm_eventlog_event_t ev;
    ev.eventnum = n.log_events;
    ev.timestamp = tick * PRONK_TICK_US;  // sim time [us]
    ev.channellen = (int32_t)std::strlen(ch);
    ev.datalen = len;
    ev.channel = const_cast<char *>(ch);
    ev.data = const_cast<void *>(data);
    if (lcm_eventlog_write_event(log, &ev) != 0) {
        std::fprintf(stderr, "pronk_sim: writing %s failed; logging stopped\n", opt.log.c_str());
        lcm_eventlog_destroy(log);
        log = nullptr;
        return;
    }
    n.log_events++;
}

void Host::publish(const char *ch, const unsigned char *b, int len, bool do_log) {
    if (len < 0) {
        std::fprintf(stderr, "pronk_sim: encoding %s failed\n", ch);
        return;
    }
    lcm_publish(lcm, ch, b, (unsigned)len);
    if (do_log) log_event(ch, b, len);
}

// Feet carrying at least kLiftoffFootN.
static int loaded_feet(const pk_low_state_t &st) {
    int n = 0;
    for (int l = 0; l < PK_NUM_LEGS; ++l) n += st.foot_force[l] >= kLiftoffFootN;
    return n;
}

bool Host::outage(const pk_low_state_t &st) {
    const int feet = loaded_feet(st);
    if (feet == PK_NUM_LEGS) stood = true;
    if (liftoff_tick < 0 && stood && feet == 0) liftoff_tick = tick;
    if (outage_from < 0) {
        const bool at = opt.fault_stop_at_tick >= 0 && tick >= opt.fault_stop_at_tick;
        const bool lo = opt.fault_stop_after_liftoff >= 0 && liftoff_tick >= 0 &&
            tick >= liftoff_tick + opt.fault_stop_after_liftoff;
        if (!at && !lo) return false;
        outage_from = tick;
        if (!opt.quiet)
            std::fprintf(stderr, "pronk_sim: state-stream outage from tick %lld (lift-off %lld), %d ms\n",
                         (long long)tick, (long long)liftoff_tick, opt.fault_stop_ms);
        if (opt.mode == Mode::Lockstep) {  // a host pause: the sim cannot advance meanwhile
            const struct timespec d = {opt.fault_stop_ms / 1000, (long)(opt.fault_stop_ms % 1000) * 1000000L};
            nanosleep(&d, nullptr);
            n.faults++;
            return false;
        }
    }
    return opt.mode == Mode::Realtime && (opt.fault_stop_ms == 0 || tick < outage_from + opt.fault_stop_ms);
}

void Host::publish_state(bool do_log) {
    if (opt.truth) {
        pks_truth_t gt;
        pks_truth(sim, &gt);
        publish(PRONK_CH_GROUND_TRUTH, buf, encode_truth(gt, buf), do_log);
    }
    pk_low_state_t st;
    pks_low_state(sim, &st);
    state_len = pronk_wire_encode_low_state(&st, state_buf, kBufSize);
    if (outage(st)) {  // not sent, not logged: the log shows what the controller got
        n.faults++;
        return;
    }
    drop_cmd = fault_hit(opt, tick, Fault::DropCmd);
    if (fault_hit(opt, tick, Fault::DropState)) {  // lost on the way: logged as sent
        n.faults++;
        if (do_log) log_event(PRONK_CH_LOW_STATE, state_buf, state_len);
        return;
    }
    if (opt.mode == Mode::Lockstep && fault_hit(opt, tick, Fault::DelayState)) {
        n.faults++;
        const struct timespec d = {opt.fault_delay_ms / 1000, (long)(opt.fault_delay_ms % 1000) * 1000000L};
        nanosleep(&d, nullptr);
    }
    publish(PRONK_CH_LOW_STATE, state_buf, state_len, do_log);
    if (fault_hit(opt, tick, Fault::DupState)) {
        n.faults++;
        lcm_publish(lcm, PRONK_CH_LOW_STATE, state_buf, (unsigned)state_len);
    }
}

void Host::publish_status(bool do_log) {
    pronk_host_status_t hs;
    std::memset(&hs, 0, sizeof hs);
    hs.tick = tick;
    hs.mode = (int8_t)(opt.mode == Mode::Realtime ? 1 : 0);
    hs.damping = (int8_t)(damping ? 1 : 0);
    hs.retransmits = n.retransmits;
    hs.missed_deadlines = n.missed_deadlines;
    hs.stale_commands = n.stale;
    hs.sim_time = (double)tick * 1e-3;
    hs.wall_time = pronk_now_s() - t0;
    publish(PRONK_CH_HOST_STATUS, buf, encode_status(hs, buf), do_log);
}

void Host::on_message(const lcm_recv_buf_t *rb, const char *ch, void *user) {
    static_cast<Host *>(user)->handle(ch, rb->data, (int)rb->data_size);
}

static bool own_channel(const char *ch) {
    return !std::strcmp(ch, PRONK_CH_LOW_STATE) || !std::strcmp(ch, PRONK_CH_GROUND_TRUTH) ||
        !std::strcmp(ch, PRONK_CH_HOST_STATUS);
}

void Host::handle(const char *ch, const void *data, int len) {
    if (own_channel(ch)) return;  // our own multicast echo (logged when published)
    const bool excluded =
        std::strcmp(ch, PRONK_CH_LOW_CMD) && log_filter && std::regex_search(ch, log_exclude);
    RxState s{opt.mode, tick, want_tick, got_cmd, drop_cmd, have_cmd, cmd, n};
    const RxResult r = rx_handle(s, ch, data, len, excluded);
    if (r.log) log_event(ch, data, len);
    if (r.malformed && n.malformed <= 10 && !opt.quiet)
        std::fprintf(stderr, "pronk_sim: malformed %s (%d bytes) ignored\n", r.malformed, len);
    if (r.stop) g_stop = 1;
}

bool Host::wait_readable(double timeout_s) { return pronk_lcm_wait(lcm, timeout_s) != 0; }

void Host::drain() {
    while (wait_readable(0.0)) lcm_handle(lcm);
}

void Host::summary(double wall) const {
    const double sim_s = (double)tick * 1e-3;
    std::printf("pronk_sim: %s done: sim %.3f s, wall %.3f s, real-time factor %.2f, retransmits %lld, "
                "missed deadlines %lld, stale %lld, missing %lld, late %lld, damping ticks %lld, "
                "ignored cmds %lld, malformed %lld, max late %.0f us, log events %lld, lift-off tick %lld, "
                "outage from tick %lld, faults injected %lld\n",
                opt.mode == Mode::Lockstep ? "lockstep" : "realtime", sim_s, wall,
                wall > 0 ? sim_s / wall : 0.0, n.retransmits, n.missed_deadlines, n.stale, n.missing, n.late,
                n.damping_ticks, n.ignored_cmds, n.malformed, n.max_late_us, n.log_events,
                (long long)liftoff_tick, (long long)outage_from, n.faults);
    std::fflush(stdout);
}

int Host::run() {
    t0 = pronk_now_s();
    int rc = opt.mode == Mode::Lockstep ? lockstep() : realtime();
    summary(pronk_now_s() - t0);
    return rc;
}

}  // namespace host
