events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 7.95}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 11.6}
  - {"type": "add", "objects": ["cup", "tray"], "to": "right_hand", "t": 17.15}
  - {"type": "add", "objects": ["cup", "tray"], "to": "world", "t": 23.75}
