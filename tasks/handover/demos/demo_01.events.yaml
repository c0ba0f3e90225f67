events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.1}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.4}
  - {"type": "add", "objects": ["baton"], "to": "right_hand", "t": 14.5}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 21.7}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 22.4}
  - {"type": "add", "objects": ["baton"], "to": "world", "t": 30.85}
