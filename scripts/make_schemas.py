"""Writes the JSON Schema of every document kind into python/railwatt/library/schemas/ (the files
the library's YAML files name for editors). A test checks that they equal `railwatt schema KIND`:
run this after a change to a document's fields."""

import json

from railwatt import schemas


def main() -> None:
    schemas.FOLDER.mkdir(parents=True, exist_ok=True)
    for kind in schemas.KINDS:
        path = schemas.file_of(kind)
        path.write_text(json.dumps(schemas.schema(kind), indent=2) + "\n", encoding="utf-8")
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
