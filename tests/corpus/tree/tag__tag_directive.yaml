%TAG !e! tag:evil.example,2024:
---
tree: !e!run Align
skills:
  Align: {primitive: Contribute, params: {motion: align}}
