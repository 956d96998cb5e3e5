# CLI smoke tests (added with the jamscope commands).
