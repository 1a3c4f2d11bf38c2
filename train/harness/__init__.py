"""The two ways to fly a jump: in process (envlib: ctypes wrapper of libpronk_env.so, or its
test double fake_env) and over LCM (hil: pronk_sim + pronk_fw in lockstep).  What both share
(channel names, command tick, harness reason codes) is in train.protocol."""
