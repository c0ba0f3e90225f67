events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.85}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.65}
  - {"type": "add", "objects": ["baton"], "to": "right_hand", "t": 14.55}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 22.25}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 23.0}
  - {"type": "add", "objects": ["baton"], "to": "world", "t": 30.65}
