; Sequential tool use, symbolic rule set.
;
; A crow-like agent reaches with its beak. A tool it holds extends its reach: with a tool that is
; long enough it can rake an object into direct reach. Some objects (a bucket down a tube) can only
; be lifted with a hook, and a pliable wire can be bent into one. Food may sit inside a container.
; The scenarios under problems/tool-use/ follow the crow experiments: a short stick that fetches a
; long stick that fetches food, and a wire bent into a hook to lift a bucket.
(define (domain tool-use)
  (:requirements :strips :typing :negative-preconditions)
  (:types thing - object
          tool item - thing
          food container - item)
  (:predicates
    (in-reach ?x - thing)              ; the beak can touch it without help
    (beak-free)
    (holding ?t - tool)
    (long-enough ?t - tool ?x - thing) ; static: held tool ?t spans the distance to ?x
    (needs-hook ?x - thing)            ; static: ?x can only be lifted, not raked
    (pliable ?t - tool)                ; static: ?t can be bent
    (bent ?t - tool)
    (inside ?f - food ?c - container)
    (eaten ?f - food))

  (:action pick-up
    :parameters (?t - tool)
    :precondition (and (in-reach ?t) (beak-free))
    :effect (and (holding ?t) (not (beak-free))))

  (:action drop
    :parameters (?t - tool)
    :precondition (holding ?t)
    :effect (and (beak-free) (not (holding ?t))))

  (:action rake
    :parameters (?t - tool ?x - thing)
    :precondition (and (holding ?t) (long-enough ?t ?x) (not (in-reach ?x)) (not (needs-hook ?x)))
    :effect (in-reach ?x))

  (:action bend
    :parameters (?t - tool)
    :precondition (and (holding ?t) (pliable ?t) (not (bent ?t)))
    :effect (bent ?t))

  (:action lift
    :parameters (?t - tool ?x - thing)
    :precondition (and (holding ?t) (bent ?t) (long-enough ?t ?x) (needs-hook ?x) (not (in-reach ?x)))
    :effect (in-reach ?x))

  (:action take-out
    :parameters (?f - food ?c - container)
    :precondition (and (in-reach ?c) (inside ?f ?c) (beak-free))
    :effect (and (in-reach ?f) (not (inside ?f ?c))))

  (:action eat
    :parameters (?f - food)
    :precondition (and (in-reach ?f) (beak-free) (not (inside ?f ?f)))
    :effect (eaten ?f)))
