description: >-
  Six tasks in one env: the three built-in roads without and with the slow front vehicle. The
  state has the front vehicle's features; a task without the obstacle reads their "none" values
  and costs eq. 11 alone.
tasks:
  - {scenario: straight, obstacle: false}
  - {scenario: junction, obstacle: false}
  - {scenario: roundabout, obstacle: false}
  - {scenario: straight, obstacle: true}
  - {scenario: junction, obstacle: true}
  - {scenario: roundabout, obstacle: true}
