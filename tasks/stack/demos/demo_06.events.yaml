events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 4.2}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 7.8}
  - {"type": "add", "objects": ["green_block"], "to": "right_hand", "t": 11.25}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 16.15}
  - {"type": "add", "objects": ["blue_block"], "to": "right_hand", "t": 19.4}
  - {"type": "add", "objects": ["blue_block"], "to": "world", "t": 24.7}
