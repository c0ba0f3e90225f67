events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 2.033333}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 4.733333}
  - {"type": "add", "objects": ["lid"], "to": "right_hand", "t": 6.733333}
  - {"type": "add", "objects": ["lid"], "to": "world", "t": 9.6}
