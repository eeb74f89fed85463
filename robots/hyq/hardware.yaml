# HyQ-class hardware map for wbc-firmware and the joint-driver emulator
# (firmware/app/hardware_yaml.hpp; every key is required, units SI).
#
# The real HyQ is hydraulic; this robot is driven through "MIT mode" CAN drivers
# (Mini Cheetah / CubeMars AK protocol, hal/can/mit_codec.hpp). No catalogue AK
# actuator reaches HyQ's 150 N m / 12 rad/s, so `hyq_mit` is a HyQ-sized actuator with
# the AK family's protocol and field widths and ranges chosen for this robot (the
# AK80-9 entry shows a catalogue model for comparison; ranges from the CubeMars manual).
#
# Why one bus per leg: at 1 Mbit/s a command (8 bytes, 135 bits worst case with
# stuffing) plus a reply (6 bytes, 115 bits) take 250 us per driver and tick; three
# drivers per bus use 75% of a 1 ms tick, twelve on one bus would need 300%
# (wbc-firmware refuses such a config and prints the computed load).
# The IMU is a CAN device on its own bus (hal/can/can_hal_imu.hpp: three 8-byte frames
# per sample, 40.5% of that bus); on a leg bus it would push the load to 115%.
robot: hyq
loop_rate: 1000        # control rate the buses must carry [Hz]
max_bus_load: 0.8      # largest accepted fraction of a bus's bit time [-]

hal:
  kd_damp: 4.0            # joint damping in the safe state [N m s/rad] (the Hal's own, not the command's)
  reply_deadline: 0.002   # a joint without a reply for this long is flagged kCommError [s]
  max_reply_age: 0.003    # an answer older than this when read is counted as a late read (used, with its stamp) [s]
  startup_timeout: 1.0    # every driver must answer the start-up read within this [s]
  plausible_margin: 0.3   # a position beyond the URDF limits by more is out of range [rad]

actuator_models:
  hyq_mit: {protocol: mit, p_max: 12.5, v_max: 30.0, kp_max: 500.0, kd_max: 50.0, t_max: 160.0}
  ak80_9:  {protocol: mit, p_max: 12.5, v_max: 50.0, kp_max: 500.0, kd_max: 5.0,  t_max: 18.0}

buses:
  - {name: leg_LF, device: can0, bitrate: 1000000, reply_id: 0}
  - {name: leg_RF, device: can1, bitrate: 1000000, reply_id: 0}
  - {name: leg_LH, device: can2, bitrate: 1000000, reply_id: 0}
  - {name: leg_RH, device: can3, bitrate: 1000000, reply_id: 0}
  - {name: imu,    device: can4, bitrate: 1000000, reply_id: 0}

imu: {bus: imu, base_id: 0x7A0}

# joint: driver. q_joint = direction * p_motor / gear + offset (hal/can/joint_map.hpp).
# Right-side hip abductors are mounted mirrored (direction -1); the knees have a 1.5:1
# belt stage, and their drivers were zeroed in the nominal posture (offset = nominal KFE).
joints:
  LF_HAA: {bus: leg_LF, id: 1, direction:  1, offset:  0.0, gear: 1.0, model: hyq_mit}
  LF_HFE: {bus: leg_LF, id: 2, direction:  1, offset:  0.0, gear: 1.0, model: hyq_mit}
  LF_KFE: {bus: leg_LF, id: 3, direction:  1, offset: -1.5, gear: 1.5, model: hyq_mit}
  RF_HAA: {bus: leg_RF, id: 1, direction: -1, offset:  0.0, gear: 1.0, model: hyq_mit}
  RF_HFE: {bus: leg_RF, id: 2, direction:  1, offset:  0.0, gear: 1.0, model: hyq_mit}
  RF_KFE: {bus: leg_RF, id: 3, direction:  1, offset: -1.5, gear: 1.5, model: hyq_mit}
  LH_HAA: {bus: leg_LH, id: 1, direction:  1, offset:  0.0, gear: 1.0, model: hyq_mit}
  LH_HFE: {bus: leg_LH, id: 2, direction:  1, offset:  0.0, gear: 1.0, model: hyq_mit}
  LH_KFE: {bus: leg_LH, id: 3, direction:  1, offset:  1.5, gear: 1.5, model: hyq_mit}
  RH_HAA: {bus: leg_RH, id: 1, direction: -1, offset:  0.0, gear: 1.0, model: hyq_mit}
  RH_HFE: {bus: leg_RH, id: 2, direction:  1, offset:  0.0, gear: 1.0, model: hyq_mit}
  RH_KFE: {bus: leg_RH, id: 3, direction:  1, offset:  1.5, gear: 1.5, model: hyq_mit}
