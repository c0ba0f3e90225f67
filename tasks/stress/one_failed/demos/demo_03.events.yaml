events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 2.1}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 4.816667}
  - {"type": "add", "objects": ["lid"], "to": "right_hand", "t": 6.933333}
  - {"type": "add", "objects": ["lid"], "to": "world", "t": 9.966667}
