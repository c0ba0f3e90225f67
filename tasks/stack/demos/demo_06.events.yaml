events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 4.65}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 8.3}
  - {"type": "add", "objects": ["green_block"], "to": "right_hand", "t": 11.45}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 16.35}
  - {"type": "add", "objects": ["blue_block"], "to": "right_hand", "t": 19.6}
  - {"type": "add", "objects": ["blue_block"], "to": "world", "t": 24.9}
