rate_hz: 10
rate_hz: 1e-300
robots:
  - id: r1
robots:
  - id: r2
