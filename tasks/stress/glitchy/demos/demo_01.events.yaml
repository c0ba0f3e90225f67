events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 3.933333}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 6.6}
