stations:
  - pose: [2.0, 2.0, 0]
? [a, b]
: 1
