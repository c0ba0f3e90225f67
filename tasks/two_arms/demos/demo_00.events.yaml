events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 6.6}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 10.5}
  - {"type": "add", "objects": ["green_block"], "to": "left_hand", "t": 14.2}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 18.85}
  - {"type": "add", "objects": ["red_block"], "to": "right_hand", "t": 22.45}
  - {"type": "add", "objects": ["red_block"], "to": "world", "t": 26.85}
