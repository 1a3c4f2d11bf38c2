"""Writes the committed seed corpus of the fuzz targets (tests/fuzz/corpus/<target>/).
Each seed is a short, meaningful input in the target's record format (see each fuzz_*.c /
fuzz_*.cpp header).  Run: python3 tests/fuzz/seeds.py   (deterministic; rewrites the files)
"""

import os

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(bytes(data))


def main():
    # fuzz_jump_tick: [start] records [kind][pairs][(idx, delta) ...]
    write("fuzz_jump_tick", "stand", [0] + [1, 0] * 200)
    write("fuzz_jump_tick", "thrust_to_flight", [2] + [1, 0] * 700 + [2, 0] * 400 + [1, 0] * 400)
    write("fuzz_jump_tick", "raw_nan", [0] + [1, 0] * 20 + [0] + [0xFF] * 200 + [3] * 20)
    write("fuzz_jump_tick", "tilt", [2] + [1, 1, 60, 100] * 300)  # quat x perturbed
    write("fuzz_jump_tick", "gaps", [1] + [0x31, 0] * 300)
    write("fuzz_jump_tick", "huge_gyro", [2] + [1, 0] * 700 + [2, 0] * 300 + [1, 0] * 30 + [4, 46, 30] * 30)
    # fuzz_jump_command: [flags] then fields (flags & 2: one byte each inside the envelope)
    write("fuzz_jump_command", "policy_mid", [2] + [128] * 24)
    write("fuzz_jump_command", "policy_fwd", [2, 1, 170, 128, 128, 128, 128, 128, 0] + [128] * 13 + [0])
    write("fuzz_jump_command", "action_mid", [3, 2] + [128] * 6 + [1] + [128] * 14)
    write("fuzz_jump_command", "shorten", [2, 3, 230, 200, 128, 128, 128, 128, 0] + [128] * 13 + [255])
    write("fuzz_jump_command", "raw", [0] + [0] * 8 + [0x00, 0x00, 0x80, 0x7F] + [0] * 40)
    # fuzz_fw_port: [mode] records [op][len][...]; op 2: standing state (delta, pairs)
    stand = [2, 0, 1, 0] * 620
    write(
        "fuzz_fw_port",
        "lockstep_jump",
        [1] + stand + [5, 0, 1, 5, 30, 0, 0, 0, 0, 0, 0, 128] + [2, 0, 1, 0] * 600,
    )
    write("fuzz_fw_port", "realtime_watchdog", [0] + [2, 0, 1, 0] * 50 + [7, 250] * 4 + [2, 0, 1, 0] * 5)
    write("fuzz_fw_port", "forged", [1] + [2, 0, 1, 0] * 30 + [2, 0, 120, 0] + [2, 0, 1, 0] * 30)
    write(
        "fuzz_fw_port",
        "replace",
        [1] + stand + [5, 0, 7, 100, 30] + [0] * 8 + [5, 0, 8, 1, 20] + [0] * 8 + [2, 0, 1, 0] * 50,
    )
    write(
        "fuzz_fw_port",
        "raw",
        [0, 0, 40] + [0x11] * 40 + [1, 0] + [0x7F] * 200 + [4, 0] + [3] * 200 + [6, 20] + [1] * 20,
    )
    # fuzz_host_rx: [mode] records [op][len][...]
    write("fuzz_host_rx", "lockstep", [0] + [1, 0] + [0] * 248 + [3, 1] + [1, 0] + [0] * 248)
    write("fuzz_host_rx", "realtime", [1] + [3, 5] + [1, 0] + [0, 0, 0, 0, 0, 0, 0, 3] + [0] * 240)
    write("fuzz_host_rx", "control", [0, 2, 9] + [0] * 8 + [1, 10, 9] + [0] * 9 + [0, 12] + [7] * 12)


if __name__ == "__main__":
    main()
