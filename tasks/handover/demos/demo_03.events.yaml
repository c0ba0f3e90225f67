events:
  - {"type": "add", "objects": ["baton"], "to": "right_hand", "t": 3.4}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 10.0}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 10.8}
  - {"type": "add", "objects": ["baton"], "to": "world", "t": 20.6}
