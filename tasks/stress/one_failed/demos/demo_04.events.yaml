events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 1.85}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 4.25}
  - {"type": "add", "objects": ["lid"], "to": "right_hand", "t": 6.15}
  - {"type": "add", "objects": ["lid"], "to": "world", "t": 8.55}
