events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 3.616667}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 6.0}
