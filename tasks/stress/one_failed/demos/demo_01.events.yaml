events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 2.3}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 5.15}
  - {"type": "add", "objects": ["lid"], "to": "right_hand", "t": 7.2}
  - {"type": "add", "objects": ["lid"], "to": "world", "t": 10.25}
