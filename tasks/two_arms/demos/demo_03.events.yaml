events:
  - {"type": "add", "objects": ["green_block"], "to": "left_hand", "t": 3.75}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 8.45}
  - {"type": "add", "objects": ["red_block"], "to": "right_hand", "t": 12.15}
  - {"type": "add", "objects": ["red_block"], "to": "world", "t": 16.65}
