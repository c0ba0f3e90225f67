events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.15}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 8.65}
  - {"type": "add", "objects": ["baton"], "to": "right_hand", "t": 13.8}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 20.4}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 21.2}
  - {"type": "add", "objects": ["baton"], "to": "world", "t": 29.3}
