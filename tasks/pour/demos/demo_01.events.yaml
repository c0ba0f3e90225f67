events:
  - {"type": "add", "objects": ["clutter_2"], "to": "right_hand", "t": 5.0}
  - {"type": "add", "objects": ["clutter_2"], "to": "world", "t": 8.9}
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 13.2}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 24.05}
