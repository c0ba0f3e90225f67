events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.25}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.6}
  - {"type": "add", "objects": ["cup", "tray"], "to": "right_hand", "t": 15.3}
  - {"type": "add", "objects": ["cup", "tray"], "to": "world", "t": 21.2}
