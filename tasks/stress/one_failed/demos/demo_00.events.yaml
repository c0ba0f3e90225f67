events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 1.616667}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 4.1}
  - {"type": "add", "objects": ["lid"], "to": "right_hand", "t": 5.983333}
  - {"type": "add", "objects": ["lid"], "to": "world", "t": 8.4}
