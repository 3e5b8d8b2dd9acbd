# Bad input: the document is a list, not a map of keys.
- kind: settle
- time: {duration_s: 0.1}
