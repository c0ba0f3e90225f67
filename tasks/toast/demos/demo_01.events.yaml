events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 8.2}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 11.8}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 17.85}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 22.65}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 25.75}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 30.35}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 33.3}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 37.95}
