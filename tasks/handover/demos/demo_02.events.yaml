events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 7.1}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 11.15}
  - {"type": "add", "objects": ["baton"], "to": "right_hand", "t": 16.7}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 24.8}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 25.6}
  - {"type": "add", "objects": ["baton"], "to": "world", "t": 34.55}
