events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 4.833333}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 7.633333}
