events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 6.75}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 10.05}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 15.65}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 20.2}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 22.95}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 29.1}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 31.8}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 36.6}
