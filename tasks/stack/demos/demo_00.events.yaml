events:
  - {"type": "add", "objects": ["green_block"], "to": "right_hand", "t": 3.7}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 9.9}
  - {"type": "add", "objects": ["blue_block"], "to": "right_hand", "t": 13.15}
  - {"type": "add", "objects": ["blue_block"], "to": "world", "t": 18.75}
