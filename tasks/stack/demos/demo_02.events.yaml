events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.3}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.15}
  - {"type": "add", "objects": ["green_block"], "to": "right_hand", "t": 13.85}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 19.8}
  - {"type": "add", "objects": ["blue_block"], "to": "right_hand", "t": 22.75}
  - {"type": "add", "objects": ["blue_block"], "to": "world", "t": 26.95}
