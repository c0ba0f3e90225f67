events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 1.65}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 4.3}
  - {"type": "add", "objects": ["lid"], "to": "right_hand", "t": 6.25}
  - {"type": "add", "objects": ["lid"], "to": "world", "t": 8.85}
