events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 1.6}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 3.866667}
  - {"type": "add", "objects": ["lid"], "to": "right_hand", "t": 5.466667}
  - {"type": "add", "objects": ["lid"], "to": "world", "t": 7.8}
