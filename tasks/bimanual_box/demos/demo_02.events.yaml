events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 6.1}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 10.1}
  - {"type": "add", "objects": ["box"], "to": "left_hand", "t": 14.15}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 18.7}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 24.35}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 24.85}
