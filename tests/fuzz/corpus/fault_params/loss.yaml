loss: 0.1
delay_ms: 20
jitter_ms: 5
duplicate: 0.01
reorder: 0.02
seed: 7
channels: "EXPLORER_.*|TRACKER"
burst_outage: "5@30"
