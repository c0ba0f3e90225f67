events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 7.4}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 11.55}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 16.85}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 22.2}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 25.2}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 30.2}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 33.2}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 37.5}
