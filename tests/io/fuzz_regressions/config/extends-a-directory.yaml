extends: .
