# pbi-speech for the arm: deploy/speech.yaml with the arm's grammar. Paths are relative to this file.
grammar: speech/arm.gram             # JSGF; <command> is decoded, the other public rules name the parse
extra_dictionary: speech/extra.dict  # words cmudict lacks ("cye")
top_rule: command
# Acoustic model, dictionary, phonetic LM of the phone loop (Debian pocketsphinx-en-us):
model: /usr/share/pocketsphinx/model/en-us/en-us
dictionary: /usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict
phone_lm: /usr/share/pocketsphinx/model/en-us/en-us-phone.lm.bin
phone_beam: 1.0e-20
# The utterance confidence (and its threshold) is pbi-speech's default model, the one
# deploy/speech.yaml spells out (its features measure how well the grammar explains the
# audio against a free phone loop, whatever the grammar).
vad:
  threshold_db: 12         # above the noise floor
  min_speech_db: 30
  onset_s: 0.05
  hangover_s: 0.25         # silence that ends an utterance; the event follows it
  preroll_s: 0.2
  max_utterance_s: 10
  partial_interval_s: 0.3
input: topic               # a WAV/raw file, "-" (stdin) or "topic" (pbi/audio)
format: auto
realtime: false
log_level: info
