events:
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 3.55}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 8.25}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 11.0}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 16.6}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 19.3}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 24.2}
