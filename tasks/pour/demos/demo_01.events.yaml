events:
  - {"type": "add", "objects": ["clutter_2"], "to": "right_hand", "t": 4.75}
  - {"type": "add", "objects": ["clutter_2"], "to": "world", "t": 8.65}
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 12.95}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 24.85}
