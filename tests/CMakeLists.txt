# GoogleTest suite
