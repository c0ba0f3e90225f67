events:
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 4.4}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 8.8}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 11.55}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 16.3}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 18.8}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 23.95}
