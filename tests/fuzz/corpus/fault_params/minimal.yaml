loss: 0.05
