events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.95}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.35}
  - {"type": "add", "objects": ["box"], "to": "left_hand", "t": 14.15}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 18.35}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 23.4}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 23.9}
