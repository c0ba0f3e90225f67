events:
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 3.7}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 8.85}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 11.55}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 16.4}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 19.4}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 23.6}
