events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 8.0}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 11.95}
  - {"type": "add", "objects": ["box"], "to": "left_hand", "t": 17.7}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 21.9}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 27.15}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 27.7}
