events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.3}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 8.8}
  - {"type": "add", "objects": ["baton"], "to": "right_hand", "t": 13.95}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 20.5}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 21.3}
  - {"type": "add", "objects": ["baton"], "to": "world", "t": 29.4}
