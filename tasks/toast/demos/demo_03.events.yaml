events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.05}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.75}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 14.75}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 19.9}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 22.85}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 28.25}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 31.5}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 36.75}
