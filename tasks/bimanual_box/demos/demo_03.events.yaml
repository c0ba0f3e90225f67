events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 7.75}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 11.7}
  - {"type": "add", "objects": ["box"], "to": "left_hand", "t": 17.4}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 21.65}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 26.85}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 27.45}
