events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.25}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.2}
  - {"type": "add", "objects": ["box"], "to": "left_hand", "t": 15.05}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 18.9}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 24.45}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 25.1}
