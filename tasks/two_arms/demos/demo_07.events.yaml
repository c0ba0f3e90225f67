events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 4.8}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 8.45}
  - {"type": "add", "objects": ["green_block"], "to": "left_hand", "t": 12.1}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 17.35}
  - {"type": "add", "objects": ["red_block"], "to": "right_hand", "t": 21.5}
  - {"type": "add", "objects": ["red_block"], "to": "world", "t": 25.4}
