# yaml-language-server: $schema=../schemas/campaign.schema.json
# AS5M062 (the paper's Sec. 5.1 survey) flown 200 times: a constant current of random speed
# and direction, the bottom control plane (effector 3) dying at a random time, and each run
# its own flight seed (sensor noise). docs/CAMPAIGNS.md describes every field.
mission: ../missions/as5m062.yaml
runs: 200
seed: 20240501
# A run takes about a second; a run still flying after this is recorded as timed_out.
timeout_s: 600
vary:
  # The mission's current: `simulation.current.constant` (speed over ground, and the
  # direction the water flows to, from north, clockwise).
  - name: current_speed
    path: simulation.current.constant.speed
    unit: m/s
    uniform: [0.0, 0.6]
  - name: current_towards
    path: simulation.current.constant.towards
    unit: deg
    uniform: [0.0, 360.0]
  # AS5M062 has no fault: this creates the mission's `simulation.faults` list with one
  # fault, the bottom control plane dead, at a placeholder time the next variation sets.
  - name: fault
    path: simulation.faults
    create: true
    values:
      - [{at: 0 s, fault: {actuator_dead: {index: 3}}}]
  - name: fault_time
    path: simulation.faults.0.at
    unit: s
    uniform: [600.0, 10800.0]
  - seed: per_run
