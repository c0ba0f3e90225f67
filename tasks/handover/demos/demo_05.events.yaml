events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 6.3}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 11.0}
  - {"type": "add", "objects": ["baton"], "to": "right_hand", "t": 15.65}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 24.3}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 25.2}
  - {"type": "add", "objects": ["baton"], "to": "world", "t": 31.95}
