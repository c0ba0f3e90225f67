events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 4.35}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 7.0}
