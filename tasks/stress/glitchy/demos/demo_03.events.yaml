events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 4.433333}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 7.6}
