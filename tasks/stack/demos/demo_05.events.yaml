events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.05}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 8.85}
  - {"type": "add", "objects": ["green_block"], "to": "right_hand", "t": 13.9}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 18.95}
  - {"type": "add", "objects": ["blue_block"], "to": "right_hand", "t": 22.4}
  - {"type": "add", "objects": ["blue_block"], "to": "world", "t": 27.05}
