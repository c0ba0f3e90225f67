events:
  - {"type": "add", "objects": ["green_block"], "to": "right_hand", "t": 3.9}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 8.85}
  - {"type": "add", "objects": ["blue_block"], "to": "right_hand", "t": 12.0}
  - {"type": "add", "objects": ["blue_block"], "to": "world", "t": 17.15}
