// wire.cpp - the host's own messages.  Fixed-size types only: nothing here allocates.
#include "wire.h"
#include <cstring>

namespace host {

int encode_truth(const pks_truth_t &gt, unsigned char *buf) {
    pronk_ground_truth_t m;
    std::memset(&m, 0, sizeof m);
    m.tick = gt.tick;
    std::memcpy(m.base_pos, gt.base_pos, sizeof m.base_pos);
    std::memcpy(m.base_quat, gt.base_quat, sizeof m.base_quat);
    std::memcpy(m.base_lin_vel, gt.base_lin_vel, sizeof m.base_lin_vel);
    std::memcpy(m.base_ang_vel, gt.base_ang_vel, sizeof m.base_ang_vel);
    std::memcpy(m.com_pos, gt.com_pos, sizeof m.com_pos);
    std::memcpy(m.com_vel, gt.com_vel, sizeof m.com_vel);
    for (int l = 0; l < PK_NUM_LEGS; ++l)
        for (int a = 0; a < 3; ++a) {
            m.foot_force[3 * l + a] = gt.foot_force[l][a];
            m.foot_pos[3 * l + a] = gt.foot_pos[l][a];
        }
    m.nonfoot_contact = (int8_t)(gt.nonfoot_contact ? 1 : 0);
    return pronk_ground_truth_t_encode(buf, 0, kBufSize, &m);
}

int encode_status(const pronk_host_status_t &hs, unsigned char *buf) {
    return pronk_host_status_t_encode(buf, 0, kBufSize, &hs);
}

}  // namespace host
