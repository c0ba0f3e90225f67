events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 4.0}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 7.85}
  - {"type": "add", "objects": ["box"], "to": "left_hand", "t": 14.05}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 17.1}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 22.8}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 23.2}
