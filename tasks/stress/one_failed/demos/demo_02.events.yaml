events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 2.0}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 4.966667}
  - {"type": "add", "objects": ["lid"], "to": "right_hand", "t": 7.0}
  - {"type": "add", "objects": ["lid"], "to": "world", "t": 9.8}
